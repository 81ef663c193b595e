// `end` in subscripts (rumoca 0.9.13 lowers it to 0; the exporter rewrites it to size(a, k)).
model EndSubscripts
  Real x[4](start = {1, 2, 3, 4}, each fixed = true);
  parameter Real M[2, 3] = [1, 2, 3; 4, 5, 6];
  Real last "x[end]";
  Real beforeLast "x[end - 1]";
  Real tail[2] "x[end-1:end]";
  Real corner "M[end, end]";
  parameter Integer idx[3] = {1, 4, 2};
  Real nested "x[idx[end]]: `end` of idx inside a subscript of x";
equation
  for i in 1:size(x, 1) loop
    der(x[i]) = -i*x[i];
  end for;
  last = x[end];
  beforeLast = x[end - 1];
  tail = x[end-1:end];
  corner = M[end, end] * time;
  nested = x[idx[end]];
end EndSubscripts;
