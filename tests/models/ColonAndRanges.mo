// Colon subscripts, ranges with and without step, and slices in equations.
model ColonAndRanges
  parameter Real A[2, 3] = [1, 2, 3; 4, 5, 6];
  Real x[5](start = {1, 2, 3, 4, 5}, each fixed = true);
  Real col[2];
  Real row[3];
  Real odd[3];
  Real mid[2];
equation
  der(x[1:2]) = -x[1:2];
  der(x[3:5]) = -2*x[3:5];
  col = A[:, 2]*x[1];
  row = A[2, :]*x[3];
  odd = x[1:2:5];
  mid = A[1, 2:3]*x[4];
end ColonAndRanges;
