// A nonlinear equation that loses its real root at t = 1: a*a = 1 - x with x = t.
model NewtonFails
  Real x(start = 0, fixed = true);
  Real a(start = 1);
equation
  der(x) = 1;
  a*a = 1 - x;
end NewtonFails;
