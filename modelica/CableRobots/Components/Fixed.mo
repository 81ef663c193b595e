within CableRobots.Components;
model Fixed "A point fixed in the world (e.g. a pulley exit)"
  parameter CableRobots.Types.Position r[3] = {0, 0, 0} "Position in the world frame";
  CableRobots.Interfaces.Frame frame "The fixed point; its force is the reaction" annotation(Placement(transformation(origin = {100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityOutput v "Velocity of the point (zero)" annotation(Placement(transformation(origin = {100, -60}, extent = {{-10, -10}, {10, 10}})));
equation
  frame.r = r;
  v.v = {0, 0, 0};
  annotation(Icon(graphics = {
      Rectangle(extent = {{-100, 70}, {-75, -70}}, lineColor = {0, 0, 0}, fillColor = {255, 255, 255}, fillPattern = FillPattern.Backward),
      Line(points = {{-75, 0}, {0, 0}}, color = {0, 0, 0}, thickness = 1),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {0, 0, 0}, fillColor = {215, 215, 215}, fillPattern = FillPattern.Solid),
      Ellipse(extent = {{-8, 8}, {8, -8}}, lineColor = {0, 0, 0}, fillColor = {0, 0, 0}, fillPattern = FillPattern.Solid),
      Line(points = {{40, 0}, {90, 0}}, color = {64, 64, 64}, thickness = 0.5),
      Text(extent = {{-150, 125}, {150, 85}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html><p>Fixes <code>frame.r = r</code>; the reaction force is whatever
the connected components need.</p></html>"));
end Fixed;
