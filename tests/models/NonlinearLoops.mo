// Nonlinear algebraic loops solved by the unrolled Newton iteration: a scalar cubic (unique real
// root a = x), a quadratic whose root is chosen by the start value (b = 2 a, not -2 a), and a
// coupled 2x2 loop (y = z = sqrt(x)).
model NonlinearLoops
  Real x(start = 1, fixed = true);
  Real a(start = 1);
  Real b(start = 1);
  Real y(start = 1);
  Real z(start = 1);
equation
  der(x) = -x;
  a^3 + a = x^3 + x;
  b*b = 4*a*a;
  y*z = x;
  y - z = 0;
end NonlinearLoops;
