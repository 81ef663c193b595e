// An unstable first-order plant under a 1 kHz sampled state feedback with zero-order hold.
model SampleHold "Sample-and-hold controller"
  parameter Real a = 1 "Plant pole (unstable)";
  parameter Real b = 2 "Input gain";
  parameter Real K = 3 "Feedback gain";
  parameter Real Ts = 0.001 "Sampling period";
  Real x(start = 1, fixed = true) "Plant state";
  output Real u(start = 0) "Held control signal";
  output Integer samples(start = 0) "Samples taken";
equation
  der(x) = a*x + b*u;
  when sample(0, Ts) then
    u = -K*x;
    samples = pre(samples) + 1;
  end when;
  annotation(experiment(StopTime = 1));
end SampleHold;
