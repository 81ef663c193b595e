within CableRobots.Components;
model AxialSpringDamper "Cable segment: a spring-damper along the line between two points that only pulls"
  import CableRobots.Types;
  parameter Boolean tensionDependentDamping = false "Damping falls with tension: d*T_ref/(T_ref + elastic force)";
  parameter Types.Force T_ref = 10 "Tension scale of the tension-dependent damping";
  parameter Types.Force fSmooth = 1e-3 "Force width of the smooth slack/taut transition";
  parameter Types.Length lEps = 1e-9 "Regularises the direction at zero length";
  CableRobots.Interfaces.Frame frame_a "Start of the segment";
  CableRobots.Interfaces.Frame frame_b "End of the segment";
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a";
  CableRobots.Interfaces.VelocityInput vb "Velocity of frame_b";
  CableRobots.Interfaces.RealInput c(unit = "N/m") "Axial stiffness";
  CableRobots.Interfaces.RealInput lRest(unit = "m") "Unstretched length";
  CableRobots.Interfaces.RealInput d(unit = "N.s/m") "Axial damping constant";
  CableRobots.Interfaces.RealInput lRestRate(unit = "m/s") "Rate of change of the unstretched length (the winch speed share)";
  Types.Length length "Distance between the points";
  Types.Length stretch "length - lRest (negative when slack)";
  Types.Velocity stretchRate "Rate of change of the stretch";
  Types.Force T "Tension (zero when slack)";
  Real e[3](each unit = "1") "Unit vector from frame_a to frame_b";
  Real taut(unit = "1") "Smooth 0 (slack) to 1 (taut) switch";
protected
  Types.Force fElastic "Smoothly clipped elastic force";
  Types.Force fTotal "Elastic plus damping force";
  Types.TranslationalDampingConstant dEff "Damping constant in effect";
equation
  length = sqrt((frame_b.r - frame_a.r)*(frame_b.r - frame_a.r) + lEps^2);
  e = (frame_b.r - frame_a.r)/length;
  stretch = length - lRest;
  // The damper acts on the elastic part only: paying cable in or out is not a deformation.
  stretchRate = e*(vb.v - va.v) - lRestRate;
  // Smooth max(0, .) of width fSmooth: C-infinity for the stiff solver, zero force when slack.
  taut = 0.5*(1 + c*stretch/sqrt((c*stretch)^2 + fSmooth^2));
  fElastic = 0.5*(c*stretch + sqrt((c*stretch)^2 + fSmooth^2));
  // The elastic force (not T) sets the tension-dependent damping: no algebraic loop.
  dEff = if tensionDependentDamping then d*T_ref/(T_ref + fElastic) else d;
  fTotal = fElastic + dEff*stretchRate*taut;
  T = taut*0.5*(fTotal + sqrt(fTotal^2 + fSmooth^2));
  frame_a.f = -T*e;
  frame_b.f = T*e;
  annotation(Icon(graphics = {Line(points = {{-100, 0}, {-60, 0}, {-50, 20}, {-30, -20}, {-10, 20},
    {10, -20}, {30, 20}, {50, -20}, {60, 0}, {100, 0}})}),
    Documentation(info = "<html>
<p>Tension T = max(0, c&middot;s + d&middot;ds/dt) with stretch s = |r<sub>b</sub>-r<sub>a</sub>| - l<sub>rest</sub>,
pulling the two points together. The stretch rate is d|r<sub>b</sub>-r<sub>a</sub>|/dt minus the input
<code>lRestRate</code>: a rest length that changes (cable paid out by a winch) does not load the damper. The max and the slack/taut switch of the damping are smoothed over
a force width <code>fSmooth</code> (1 mN by default), so the force is infinitely differentiable, exactly
continuous and practically zero for a slack segment (below 1e-9 N once slack by more than a few
fSmooth/c). With <code>tensionDependentDamping</code> the damping constant falls with tension,
d&middot;T<sub>ref</sub>/(T<sub>ref</sub> + c&middot;s), as the paper's experiments suggest (its future work).
The length is regularised by <code>lEps</code>, so no NaN appears at zero length.</p>
</html>"));
end AxialSpringDamper;
