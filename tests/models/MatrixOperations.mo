// Matrix-vector products, transpose, cross, identity, matrix-matrix products.
model MatrixOperations
  parameter Real A[2, 2] = [-1, 2; 0, -3];
  Real x[2](start = {1, 2}, each fixed = true);
  Real c[3];
  Real I3[3, 3];
  Real B[2, 2];
  Real q;
equation
  der(x) = transpose(A)*x;
  c = cross({1, 0, 0}, {0, x[1], 0});
  I3 = identity(3)*x[2];
  B = A*A;
  q = x*(A*x);
end MatrixOperations;
