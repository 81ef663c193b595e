// Array state whose start is an array expression of a parameter array (each fixed).
model StartArrayExpression
  parameter Real v[3] = {1, 2, 3};
  Real x[3](start = 2*v + {0.5, 0, -0.5}, each fixed = true);
equation
  der(x) = -v .* x;
end StartArrayExpression;
