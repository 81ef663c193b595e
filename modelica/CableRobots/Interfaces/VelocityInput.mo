within CableRobots.Interfaces;
connector VelocityInput "Velocity of a point, as an input"
  input CableRobots.Types.Velocity v[3] "Velocity in the world frame";
  annotation(
    Icon(graphics = {Polygon(points = {{-100, 100}, {100, 0}, {-100, -100}, {-100, 100}},
      lineColor = {0, 127, 0}, fillColor = {0, 127, 0}, fillPattern = FillPattern.Solid)}),
    Diagram(graphics = {Polygon(points = {{-50, 50}, {50, 0}, {-50, -50}, {-50, 50}},
      lineColor = {0, 127, 0}, fillColor = {0, 127, 0}, fillPattern = FillPattern.Solid),
      Text(extent = {{-200, 120}, {200, 60}}, textString = "%name", textColor = {0, 127, 0})}));
end VelocityInput;
