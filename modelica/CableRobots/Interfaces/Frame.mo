within CableRobots.Interfaces;
connector Frame "A point in space: position and the force acting through it"
  CableRobots.Types.Position r[3] "Position in the world frame";
  flow CableRobots.Types.Force f[3] "Force on the component at this point (world frame)";
  annotation(Icon(graphics = {Rectangle(extent = {{-100, 100}, {100, -100}}, lineColor = {95, 95, 95},
    fillColor = {192, 192, 192}, fillPattern = FillPattern.Solid, lineThickness = 0.5)}),
    Documentation(info = "<html><p>Position r (m) and flow force f (N), both in the world frame.</p></html>"));
end Frame;
