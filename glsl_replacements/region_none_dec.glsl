// No focus region: every crossing is focus (the focus code's region hooks fold away).
bool fc_focusHere(vec3 p, bool crossing)
{
  return true;
}

float fc_hitWeight(vec3 p)
{
  return 1.0;
}
