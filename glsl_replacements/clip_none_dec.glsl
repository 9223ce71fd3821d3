// No cropping box or clip plane: nothing is cut (the focus code's clip hooks fold away).
vec3 fc_clipStart(vec3 a, vec3 b)
{
  return a;
}

vec3 fc_clipCapGradient()
{
  return vec3(0.0);
}

float fc_clipExit(vec3 p, vec3 d)
{
  return 1e30;
}

bool fc_clipKeeps(vec3 p)
{
  return true;
}
