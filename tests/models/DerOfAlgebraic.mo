// der() of algebraic variables (index reduction): y = 2 x + time is algebraic, z = der(y).
model DerOfAlgebraic
  Real x(start = 1, fixed = true);
  Real y;
  Real z;
equation
  der(x) = -x;
  y = 2*x + time;
  z = der(y);
end DerOfAlgebraic;
