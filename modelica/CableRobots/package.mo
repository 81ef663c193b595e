within;
package CableRobots "Cable-driven parallel robots with a dynamic, extensible cable (after Othman et al. 2018)"
  annotation(
    version = "0.1.0",
    Documentation(info = "<html>
<p>A self-contained library (no Modelica Standard Library needed) for simulating cable-driven
parallel robots whose cables change length, mass and stiffness during the motion, after
M F Othman et al., <i>A cable-driven parallel robots application: modelling and simulation
of a dynamic cable model in Dymola</i>, IOP Conf. Ser.: Mater. Sci. Eng. 352 (2018) 012005.</p>
<p>The cable comes in the paper's three layers:
<a href=\"modelica://CableRobots.Cables.ElementaryCable\">ElementaryCable</a> (one lumped
element), <a href=\"modelica://CableRobots.Cables.IntermediateCable\">IntermediateCable</a>
(a chain of nElm elements plus the extra spring) and
<a href=\"modelica://CableRobots.Cables.ExtensibleCable\">ExtensibleCable</a> (the parameter
dialog of the paper's Figure 4). Mechanics are point masses in 3D: a
<a href=\"modelica://CableRobots.Interfaces.Frame\">Frame</a> carries a position and a force;
velocities travel in causal connectors beside it.</p>
</html>"));
end CableRobots;
