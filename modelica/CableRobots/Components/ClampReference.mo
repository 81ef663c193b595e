within CableRobots.Components;
model ClampReference "Virtual point behind a world-fixed cable end: makes the first bending spring act against the world"
  import CableRobots.Types;
  parameter Real direction[3] = {1, 0, 0} "Clamped direction of the cable at frame_a (need not be normalised)";
  parameter Types.Length lever = 0.1 "Distance of the virtual point behind frame_a";
  CableRobots.Interfaces.Frame frame_a "The clamped cable end";
  CableRobots.Interfaces.Frame frame_p "Virtual point frame_a - lever*direction";
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a";
  CableRobots.Interfaces.VelocityOutput vp "Velocity of the virtual point";
equation
  frame_p.r = frame_a.r - lever*direction/sqrt(direction*direction);
  vp.v = va.v;
  // The clamp's reaction goes to whatever holds frame_a (a fixed point: its moment is absorbed there).
  frame_a.f + frame_p.f = zeros(3);
  annotation(Icon(graphics = {Rectangle(extent = {{-60, 60}, {0, -60}}, fillPattern = FillPattern.Backward), Line(points = {{0, 0}, {100, 0}})}),
    Documentation(info = "<html><p>A massless rigid extension of a <b>world-fixed</b> frame_a: the
bending spring-damper of the first cable element then measures the cable angle against
<code>direction</code>, like a clamp spring. Its reaction is passed to frame_a as a force only, which
is exact for a fixed end (the world absorbs the moment) and not meant for moving ends.</p></html>"));
end ClampReference;
