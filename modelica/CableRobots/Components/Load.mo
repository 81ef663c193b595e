within CableRobots.Components;
model Load "A point mass of constant mass (a load hanging on a cable)"
  parameter CableRobots.Types.Mass m = 1 "Mass";
  parameter CableRobots.Types.Position r_start[3] = {0, 0, 0} "Initial position" annotation(Dialog(group = "Initialization"));
  parameter CableRobots.Types.Acceleration g[3] = {0, 0, -9.81} "Gravity (world frame)";
  parameter CableRobots.Types.TranslationalDampingConstant dDrag = 0 "Linear drag";
  CableRobots.Interfaces.Frame frame "Where the load is";
  CableRobots.Interfaces.VelocityOutput v "Velocity of the load";
  PointMass body(r_start = r_start, g = g, dDrag = dDrag);
equation
  body.m = m;
  connect(body.frame, frame);
  connect(body.v, v);
  annotation(Icon(graphics = {Rectangle(extent = {{-40, 40}, {40, -40}}, fillColor = {128, 128, 128},
    fillPattern = FillPattern.Solid)}));
end Load;
