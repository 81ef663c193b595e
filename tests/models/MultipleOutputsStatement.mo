// A function with several outputs: in an equation (s, d) = f(x, t), in another function as
// a call statement (s, d) := f(x, y), and with a trailing output skipped: (a, ) = f(x).
// Expected: s = x + t, d = x - t, p = x t, only = t + x.
package MultipleOutputsStatement
  function divmod "quotient and remainder-like pair"
    input Real x;
    input Real y;
    output Real s;
    output Real d;
  algorithm
    s := x + y;
    d := x - y;
  end divmod;

  function product2
    input Real x;
    input Real y;
    output Real p;
  protected
    Real s;
    Real d;
  algorithm
    (s, d) := divmod(x, y);
    p := (s*s - d*d)/4;
  end product2;

  model Test
    Real x(start = 2, fixed = true);
    Real s;
    Real d;
    Real p;
    Real only;
  equation
    der(x) = -x;
    (s, d) = divmod(x, time);
    p = product2(x, time);
    (only, ) = divmod(time, x);
  end Test;
end MultipleOutputsStatement;
