// sum, product, max, min over arrays, and sum with a reduction iterator.
model Reductions
  parameter Real v[4] = {1, 2, 3, 4};
  parameter Real total = sum(v);
  Real x[3](start = {1, 2, 3}, each fixed = true);
  output Real s;
  output Real p;
  output Real mx;
  output Real mn;
  output Real sq;
equation
  der(x) = -{1, 2, 3} .* x;
  s = sum(x) + total;
  p = product(x);
  mx = noEvent(max(x));
  mn = noEvent(min(x));
  sq = sum(x[i]^2 for i in 1:3);
end Reductions;
