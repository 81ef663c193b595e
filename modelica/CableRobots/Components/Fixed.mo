within CableRobots.Components;
model Fixed "A point fixed in the world (e.g. a pulley exit)"
  parameter CableRobots.Types.Position r[3] = {0, 0, 0} "Position in the world frame";
  CableRobots.Interfaces.Frame frame "The fixed point; its force is the reaction";
  CableRobots.Interfaces.VelocityOutput v "Velocity of the point (zero)";
equation
  frame.r = r;
  v.v = {0, 0, 0};
  annotation(Icon(graphics = {Line(points = {{-80, -40}, {80, -40}}), Line(points = {{0, -40}, {0, 40}})}),
    Documentation(info = "<html><p>Fixes <code>frame.r = r</code>; the reaction force is whatever
the connected components need.</p></html>"));
end Fixed;
