// Cropping box and clip planes (scene section "clip"). fc_clipPlanes holds fc_clipCount world
// (LPS mm) planes, 4 floats each: (n, d) keeps the points x with n.x + d >= 0 (a cropping box is
// six of them). What they keep is convex, so each ray (clip_init.glsl) and each shadow ray
// (fc_clipExit) keeps one interval of itself: the samples outside it are never taken, and what is
// cut away is absent for the context, the focus and the shadows alike.
vec4 fc_clipTex[10];   // the planes in texture coordinates, set per ray
vec3 fc_clipBegin;     // where the ray enters the kept part (texture coordinates)
vec3 fc_clipEnd;       // where the ray leaves it
int fc_capPlane = -1;  // the plane a cap (a cut through the focus object) lies on, -1: none

// The start of a bracket that begins at a cut-away point a and ends at a kept sample b: the
// point where the segment enters the kept part (a itself when a is kept), remembering the plane.
vec3 fc_clipStart(vec3 a, vec3 b)
{
  float t = 0.0;
  fc_capPlane = -1;
  for (int i = 0; i < fc_clipCount; ++i)
  {
    float fa = dot(fc_clipTex[i].xyz, a) + fc_clipTex[i].w;
    float fb = dot(fc_clipTex[i].xyz, b) + fc_clipTex[i].w;
    if (fa < 0.0 && fb > fa)
    {
      float s = min(fa / (fa - fb), 1.0);
      if (s > t)
      {
        t = s;
        fc_capPlane = i;
      }
    }
  }
  return mix(a, b, t);
}

// The texture-space gradient of a cap on a clip plane (pointing into the kept part, where the
// object lies); zero when the cap is not on a plane (a face of the volume's box).
vec3 fc_clipCapGradient()
{
  return fc_capPlane >= 0 ? fc_clipTex[fc_capPlane].xyz : vec3(0.0);
}

// Whether the point p (texture coordinates) lies in the kept part: for the context's ambient
// occlusion, whose neighbours in a cut-away part are empty like every other cut-away sample.
bool fc_clipKeeps(vec3 p)
{
  for (int i = 0; i < fc_clipCount; ++i)
  {
    if (dot(fc_clipTex[i].xyz, p) + fc_clipTex[i].w < 0.0)
    {
      return false;
    }
  }
  return true;
}

// How far (in the units of d) the ray from the kept point p along d stays in the kept part.
float fc_clipExit(vec3 p, vec3 d)
{
  float t = 1e30;
  for (int i = 0; i < fc_clipCount; ++i)
  {
    float df = dot(fc_clipTex[i].xyz, d);
    if (df < 0.0)
    {
      t = min(t, max(-(dot(fc_clipTex[i].xyz, p) + fc_clipTex[i].w) / df, 0.0));
    }
  }
  return t;
}
