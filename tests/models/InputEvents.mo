// Events of an input: a relation on it (state event of the input signal) and a when-clause
// whose guard rumoca writes with pre() of the input.
model InputEvents "Switch driven by an input"
  input Real u(start = 0) "Drive signal";
  Real x(start = 0, fixed = true) "Time the switch was on";
  output Real y "1 while u > 0.5";
  output Integer n(start = 0) "Times u rose above 0.5";
  output Real tUp(start = -1) "Last time u rose above 0.5";
equation
  y = if u > 0.5 then 1 else 0;
  der(x) = y;
  when u > 0.5 then
    n = pre(n) + 1;
    tUp = time;
  end when;
end InputEvents;
