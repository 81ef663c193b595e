within CableRobots;
package Examples "Models to simulate (each is exported to an FMU by `make fmus`)"
  annotation(Documentation(info = "<html><p>SagTest reproduces the paper's static validation
(Table 6); CableDrop releases a hanging load for the cable's dynamics.</p></html>"),
    Icon(graphics = {
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {200, 200, 200}, fillColor = {248, 248, 248}, fillPattern = FillPattern.HorizontalCylinder, radius = 25),
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {128, 128, 128}, radius = 25),
      Polygon(points = {{-36, 60}, {64, 0}, {-36, -60}, {-36, 60}}, lineColor = {0, 0, 255}, pattern = LinePattern.None, fillColor = {75, 138, 73}, fillPattern = FillPattern.Solid)}));
end Examples;
