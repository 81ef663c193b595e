// A mass hanging on an elastic cable that can only pull, started far enough below its rest
// position that the cable goes slack: the tension max(0, c*stretch) switches at events. The
// same mass on the smooth form of the library's AxialSpringDamper runs beside it.
model SlackCable "Mass bouncing on a cable that goes slack"
  parameter Real m = 1 "Mass";
  parameter Real c = 100 "Cable stiffness";
  parameter Real l0 = 1 "Unstretched length";
  parameter Real g = 9.81 "Gravity (positive down)";
  parameter Real A = 0.2 "Initial stretch beyond equilibrium";
  parameter Real fSmooth = 1e-4 "Force width of the smooth form";
  Real x(start = l0 + m*g/c + A, fixed = true) "Position below the anchor";
  Real v(start = 0, fixed = true);
  Real xs(start = l0 + m*g/c + A, fixed = true) "Position, smooth form";
  Real vs(start = 0, fixed = true);
  output Real T "Tension, event form";
  output Real Ts "Tension, smooth form";
  output Boolean slack(start = false) "Cable slack (event form)";
  output Real tSlack(start = -1) "Last time the cable went slack";
  output Real tTaut(start = -1) "Last time it became taut again";
equation
  T = max(0, c*(x - l0));
  Ts = 0.5*(c*(xs - l0) + sqrt((c*(xs - l0))^2 + fSmooth^2));
  der(x) = v;
  m*der(v) = m*g - T;
  der(xs) = vs;
  m*der(vs) = m*g - Ts;
  slack = x < l0;
  when slack then
    tSlack = time;
  end when;
  when not slack then
    tTaut = time;
  end when;
  annotation(experiment(StopTime = 2));
end SlackCable;
