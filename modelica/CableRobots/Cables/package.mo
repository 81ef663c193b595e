within CableRobots;
package Cables "The extensible cable in the paper's three layers"
  annotation(Documentation(info = "<html>
<p>Step 1, <a href=\"modelica://CableRobots.Cables.ElementaryCable\">ElementaryCable</a>: one
element. Step 2, <a href=\"modelica://CableRobots.Cables.IntermediateCable\">IntermediateCable</a>:
nElm elements in a chain plus the extra spring. Step 3,
<a href=\"modelica://CableRobots.Cables.ExtensibleCable\">ExtensibleCable</a>: the user interface
with the parameters of the paper's Figure 4 and eqs. (7)&ndash;(11).</p></html>"));
end Cables;
