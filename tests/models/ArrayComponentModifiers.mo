// Arrays of components with each, vector and matrix modifiers.
package ArrayComponentModifiers
  model Decay
    parameter Real k = 1;
    Real x(start = 1, fixed = true);
  equation
    der(x) = -k*x;
  end Decay;

  model Linear2
    parameter Real A[2, 2] = identity(2);
    Real x[2](each start = 1, each fixed = true);
  equation
    der(x) = -A*x;
  end Linear2;

  model Top
    Decay d[3](k = {1, 2, 3}, each x(start = 2));
    Linear2 l(A = [2, 0; 0, 3], x(start = {1, 5}));
  end Top;
end ArrayComponentModifiers;
