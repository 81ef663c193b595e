within CableRobots;
package Components "Mechanical elements of the point-mass cable model"
  annotation(Documentation(info = "<html><p>Point masses, pull-only axial spring-dampers, bending
spring-dampers between neighbouring segments, fixed points and the sag test's slider.</p></html>"),
    Icon(graphics = {
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {200, 200, 200}, fillColor = {248, 248, 248}, fillPattern = FillPattern.HorizontalCylinder, radius = 25),
      Rectangle(extent = {{-100, -100}, {100, 100}}, lineColor = {128, 128, 128}, radius = 25),
      Line(points = {{-80, 0}, {-60, 0}, {-50, 25}, {-30, -25}, {-10, 25}, {0, 0}, {20, 0}}, color = {0, 0, 0}, thickness = 0.5),
      Ellipse(extent = {{20, 30}, {80, -30}}, lineColor = {0, 0, 0}, fillColor = {95, 95, 95}, fillPattern = FillPattern.Sphere)}));
end Components;
