// extends with modifiers on a parameter and a start value, plus added equations.
package ExtendsModifiers
  partial model Base
    parameter Real k = 1;
    Real x(start = 1, fixed = true);
  equation
    der(x) = -k*x;
  end Base;

  model Derived
    extends Base(k = 3, x(start = 2));
    output Real y;
  equation
    y = 2*x;
  end Derived;
end ExtendsModifiers;
