// noEvent(max(...)) and noEvent(if ...) on time-varying arguments (no events needed).
model NoEventExpressions
  Real x(start = 1, fixed = true);
  Real y(start = 0, fixed = true);
  output Real m;
  output Real c;
  output Real a;
equation
  der(x) = -x;
  m = noEvent(max(x, 0.5));
  c = noEvent(if x > 0.5 then x else 0.5);
  a = abs(x - 0.5);
  der(y) = noEvent(if time < 1 then 1 else 2);
end NoEventExpressions;
