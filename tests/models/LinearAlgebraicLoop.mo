// A coupled linear algebraic system (solved symbolically as one block), with a
// parameter in its matrix.
model LinearAlgebraicLoop
  parameter Real c = 2;
  Real a;
  Real b;
  Real x(start = 1, fixed = true);
equation
  a + c*b = time;
  3*a - b = x;
  der(x) = -x;
end LinearAlgebraicLoop;
