within CableRobots;
package Platforms "Moving platforms the cables pull on"
  annotation(Documentation(info = "<html><p>A 6-DOF rigid platform with attachment frames for the cables.</p></html>"),
    Icon(graphics = {
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {200, 200, 200}, fillColor = {248, 248, 248}, fillPattern = FillPattern.HorizontalCylinder, radius = 25),
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {128, 128, 128}, radius = 25),
      Rectangle(extent = {{-70, 35}, {70, -35}}, lineColor = {0, 0, 0}, fillColor = {192, 192, 192}, fillPattern = FillPattern.Solid, lineThickness = 0.5)}));
end Platforms;
