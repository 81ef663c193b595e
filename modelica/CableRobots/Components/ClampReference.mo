within CableRobots.Components;
model ClampReference "Virtual point behind a world-fixed cable end: makes the first bending spring act against the world"
  import CableRobots.Types;
  parameter Real direction[3](each unit = "m") = {1, 0, 0} "Clamped direction of the cable at frame_a (need not be normalised)";
  parameter Types.Length lever = 0.1 "Distance of the virtual point behind frame_a";
  CableRobots.Interfaces.Frame frame_a "The clamped cable end" annotation(Placement(transformation(origin = {-100, 40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_p "Virtual point frame_a - lever*direction" annotation(Placement(transformation(origin = {100, 40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a" annotation(Placement(transformation(origin = {-100, -40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityOutput vp "Velocity of the virtual point" annotation(Placement(transformation(origin = {100, -40}, extent = {{-10, -10}, {10, 10}})));
equation
  frame_p.r = frame_a.r - lever*direction/sqrt(direction*direction);
  vp.v = va.v;
  // The clamp's reaction goes to whatever holds frame_a (a fixed point: its moment is absorbed there).
  frame_a.f + frame_p.f = zeros(3);
  annotation(Icon(graphics = {
      Rectangle(extent = {{-60, 80}, {-30, -80}}, lineColor = {0, 0, 0}, fillColor = {255, 255, 255}, fillPattern = FillPattern.Backward),
      Line(points = {{-100, 40}, {-60, 40}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{-30, 40}, {90, 40}}, color = {95, 95, 95}, pattern = LinePattern.Dash),
      Line(points = {{-100, -40}, {90, -40}}, color = {0, 127, 0}, pattern = LinePattern.Dash),
      Text(extent = {{-20, 30}, {90, -30}}, textString = "lever=%lever", textColor = {128, 128, 128}),
      Text(extent = {{-150, 125}, {150, 85}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html><p>A massless rigid extension of a <b>world-fixed</b> frame_a: the
bending spring-damper of the first cable element then measures the cable angle against
<code>direction</code>, like a clamp spring. Its reaction is passed to frame_a as a force only, which
is exact for a fixed end (the world absorbs the moment) and not meant for moving ends.</p></html>"));
end ClampReference;
