within CableRobots.Interfaces;
connector Frame "A point in space: position and the force acting through it"
  CableRobots.Types.Position r[3] "Position in the world frame";
  flow CableRobots.Types.Force f[3] "Force on the component at this point (world frame)";
  annotation(
    Icon(graphics = {Rectangle(extent = {{-100, 100}, {100, -100}}, lineColor = {95, 95, 95},
      fillColor = {192, 192, 192}, fillPattern = FillPattern.Solid, lineThickness = 0.5),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {64, 64, 64}, fillColor = {64, 64, 64},
      fillPattern = FillPattern.Solid)}),
    Diagram(graphics = {Rectangle(extent = {{-50, 50}, {50, -50}}, lineColor = {95, 95, 95},
      fillColor = {192, 192, 192}, fillPattern = FillPattern.Solid, lineThickness = 0.5),
      Ellipse(extent = {{-20, 20}, {20, -20}}, lineColor = {64, 64, 64}, fillColor = {64, 64, 64},
      fillPattern = FillPattern.Solid),
      Text(extent = {{-200, 120}, {200, 60}}, textString = "%name", textColor = {64, 64, 64})}),
    Documentation(info = "<html><p>Position r (m) and flow force f (N), both in the world frame.</p></html>"));
end Frame;
