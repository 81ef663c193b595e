// A stiff linear ODE (time constants 1 s and 1e-4 s) driven by cos(t):
// x = cos t + (x0 - 1) exp(-lambda t) solves der(x) = -lambda (x - cos t) - sin t.
model StiffLinear
  parameter Real lambda = 1e4;
  Real x(start = 3, fixed = true);
  Real y[2](start = {1, 1}, each fixed = true);
equation
  der(x) = -lambda*(x - cos(time)) - sin(time);
  der(y) = [-1, 1; 0, -lambda]*y;
end StiffLinear;
