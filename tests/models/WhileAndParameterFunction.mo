// Functions evaluated on parameters: a while loop (Newton iteration for sqrt) called in
// an equation, and a for loop called in a parameter binding (a calculatedParameter).
package WhileAndParameterFunction
  function newtonSqrt
    input Real a;
    input Integer iterations = 30;
    output Real r;
  protected
    Integer k;
  algorithm
    r := max(a, 1);
    k := 0;
    while k < iterations loop
      r := 0.5*(r + a/r);
      k := k + 1;
    end while;
  end newtonSqrt;

  function forSqrt
    input Real a;
    output Real r;
  algorithm
    r := max(a, 1);
    for k in 1:30 loop
      r := 0.5*(r + a/r);
    end for;
  end forSqrt;

  model Test
    parameter Real a = 7;
    parameter Real b = 2;
    parameter Real r = forSqrt(b) "sqrt(b)";
    Real x(start = 1, fixed = true);
    Real y(start = 1, fixed = true);
  equation
    der(x) = -newtonSqrt(a)*x;
    der(y) = -r*y;
  end Test;
end WhileAndParameterFunction;
