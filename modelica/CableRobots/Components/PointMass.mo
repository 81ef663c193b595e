within CableRobots.Components;
model PointMass "Lumped mass with variable mass input, gravity and optional linear drag"
  import CableRobots.Types;
  parameter Types.Position r_start[3] = {0, 0, 0} "Initial position" annotation(Dialog(group = "Initialization"));
  parameter Types.Velocity v_start[3] = {0, 0, 0} "Initial velocity" annotation(Dialog(group = "Initialization"));
  parameter Types.Acceleration g[3] = {0, 0, -9.81} "Gravity (world frame)";
  parameter Types.TranslationalDampingConstant dDrag = 0 "Linear drag on the absolute velocity (e.g. air)";
  CableRobots.Interfaces.Frame frame "Where the mass is" annotation(Placement(transformation(origin = {-100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityOutput v "Velocity of the mass" annotation(Placement(transformation(origin = {100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.RealInput m(unit = "kg") "Mass" annotation(Placement(transformation(origin = {0, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  Types.Position r[3](start = r_start, each fixed = true) "Position";
  Types.Velocity vel[3](start = v_start, each fixed = true) "Velocity";
equation
  frame.r = r;
  v.v = vel;
  der(r) = vel;
  // The mass changes as cable is paid in or out; the momentum carried by that material is neglected.
  m*der(vel) = m*g + frame.f - dDrag*vel;
  annotation(Icon(graphics = {
      Line(points = {{-100, 0}, {-40, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{40, 0}, {100, 0}}, color = {0, 127, 0}),
      Line(points = {{0, 90}, {0, 40}}, color = {0, 0, 127}),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {0, 0, 0}, fillColor = {95, 95, 95}, fillPattern = FillPattern.Sphere),
      Text(extent = {{-150, -50}, {150, -85}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html><p>m&middot;dv/dt = m&middot;g + f - d<sub>drag</sub>&middot;v,
dr/dt = v. The mass is an input (it follows the cable length, eq. (10)/(11) of the paper); the
momentum flux of material entering or leaving the element is neglected.</p></html>"));
end PointMass;
