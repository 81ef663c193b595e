// Functions returning scalars: for-loop, if-statement on a symbolic condition,
// protected locals, default arguments, named arguments, a function calling a function.
package ScalarFunctions
  function poly "c[1] + c[2] x + c[3] x^2 + ..."
    input Real x;
    input Real c[:];
    output Real y;
  protected
    Real p;
  algorithm
    y := 0;
    p := 1;
    for i in 1:size(c, 1) loop
      y := y + c[i]*p;
      p := p*x;
    end for;
  end poly;

  function sat "clip x to [-lim, lim]"
    input Real x;
    input Real lim = 1;
    output Real y;
  algorithm
    if x > lim then
      y := lim;
    elseif x < -lim then
      y := -lim;
    else
      y := x;
    end if;
  end sat;

  function twice
    input Real x;
    input Real scale = 2;
    output Real y;
  algorithm
    y := scale*sat(x, lim = 10);
  end twice;

  model Test
    Real x(start = 0, fixed = true);
    output Real p;
    output Real s1;
    output Real s2;
    output Real t2;
  equation
    der(x) = poly(time, {1, 2, 3});
    p = poly(c = {1, -1}, x = time);
    s1 = sat(2*sin(time));
    s2 = sat(2*sin(time), lim = 1.5);
    t2 = twice(time, scale = 3);
  end Test;
end ScalarFunctions;
