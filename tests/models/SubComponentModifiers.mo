// Modifiers on sub-components: parameter values and nested start modifiers.
package SubComponentModifiers
  model Decay
    parameter Real k = 1;
    Real x(start = 1, fixed = true);
  equation
    der(x) = -k*x;
  end Decay;

  model Top
    Decay d1(k = 2);
    Decay d2(k = 3, x(start = 4));
    output Real s;
  equation
    s = d1.x + d2.x;
  end Top;
end SubComponentModifiers;
