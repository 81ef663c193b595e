// Steady-state initialisation der(x) = 0: x starts at b/a and stays there;
// y is a fixed-start state driven by x: y = x_ss (1 - exp(-t)).
model SteadyStateInit
  parameter Real a = 2;
  parameter Real b = 3;
  Real x(start = 10);
  Real y(start = 0, fixed = true);
initial equation
  der(x) = 0;
equation
  der(x) = b - a*x;
  der(y) = x - y;
end SteadyStateInit;
