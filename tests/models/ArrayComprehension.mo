// Array comprehensions {expr for i in range}, also two-dimensional.
model ArrayComprehension
  parameter Integer n = 3;
  Real x(start = 1, fixed = true);
  Real v[n];
  Real M[2, n];
  Real k[n] = {i^2 for i in 1:n};
equation
  der(x) = -x;
  v = {i*x for i in 1:n};
  M = {{i + j*x for j in 1:n} for i in 1:2};
end ArrayComprehension;
