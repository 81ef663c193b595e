// Conditions known at translation time (loop indices, parameters) select their branch before
// the branch not taken is evaluated: u[i+1] would be out of range for i = n.
model ConditionalComprehension
  parameter Integer n = 4;
  parameter Boolean useSecond = false;
  Real u[n](start = {1, 2, 3, 4}, each fixed = true);
  Real shifted[n] "u[i+1], 0 after the last";
  Real diff[n];
  Real chosen;
equation
  der(u) = -u;
  shifted = {if i == n then 0 else u[i+1] for i in 1:n};
  for i in 1:n loop
    if i == 1 then
      diff[i] = u[i];
    else
      diff[i] = u[i] - u[i-1];
    end if;
  end for;
  chosen = if useSecond then u[n+1] else u[1];
end ConditionalComprehension;
