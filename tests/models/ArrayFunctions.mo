// Functions returning vectors and matrices (for-loops, matrix literals), and a function
// with several outputs used as (r, phi) = f(x).
package ArrayFunctions
  function rot "2-D rotation matrix"
    input Real a;
    output Real R[2, 2];
  algorithm
    R := [cos(a), -sin(a); sin(a), cos(a)];
  end rot;

  function scaled
    input Real v[:];
    input Real s;
    output Real w[size(v, 1)];
  algorithm
    for i in 1:size(v, 1) loop
      w[i] := s*v[i];
    end for;
  end scaled;

  function dyad "outer product with nested loops"
    input Real a[:];
    input Real b[:];
    output Real M[size(a, 1), size(b, 1)];
  algorithm
    for i in 1:size(a, 1) loop
      for j in 1:size(b, 1) loop
        M[i, j] := a[i]*b[j];
      end for;
    end for;
  end dyad;

  function polar
    input Real x;
    input Real y;
    output Real r;
    output Real phi;
  algorithm
    r := sqrt(x^2 + y^2);
    phi := atan2(y, x);
  end polar;

  model Test
    parameter Real w = 0.5;
    Real q[2] "rotated point";
    Real v[3];
    Real M[2, 3];
    Real r;
    Real phi;
    Real x[2](start = {1, 0}, each fixed = true);
  equation
    q = rot(w*time)*{2, 0};
    v = scaled({1, 2, 3}, time);
    M = dyad({1, 2}, {time, 1, -time});
    (r, phi) = polar(q[1], q[2]);
    der(x) = scaled(x, -1);
  end Test;
end ArrayFunctions;
