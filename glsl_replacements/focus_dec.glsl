// Focus isosurface: globals and the once-per-ray helpers (window depth).
// Inserted after VTK's computeRayDirection(); the refinement, gradient and shading-model
// snippets follow.

float fc_isoN = 2.0;           // focus isovalue in VTK's normalised scalar units, set per ray
bool fc_seeking = true;        // still looking for the first crossing along this ray
bool fc_hit = false;           // the sample loop stopped at a crossing
vec3 fc_belowPos = vec3(0.0);  // last sample below the isovalue (texture coordinates)
vec3 fc_abovePos = vec3(0.0);  // first sample at or above it
float fc_belowValue = 0.0;     // the value at fc_belowPos; fc_isoN: not fetched (box entry, skipped)
float fc_aboveValue = 0.0;     // the value at fc_abovePos
float fc_focusDepth = -1.0;    // window depth of the refined hit, -1 when none
float fc_facing = 1.0;         // |N.V| at the hit
float fc_pixelMM = 0.0;        // size of a pixel at the hit's depth, in mm
mat4 fc_texToView;             // texture coordinates -> eye, set per ray
vec4 fc_raw = vec4(0.0);       // the current sample, as fetched from the volume texture

float fc_value(vec3 p)
{
  return texture3D(in_volume[0], p).r * in_volume_scale[0].r + in_volume_bias[0].r;
}

// Window-space depth in [0, 1] of a point in texture coordinates.
float fc_windowDepth(vec3 p)
{
  vec4 clip = in_projectionMatrix * fc_texToView * vec4(p, 1.0);
  float ndcZ = clip.z / clip.w;
  return 0.5 * (gl_DepthRange.far - gl_DepthRange.near) * ndcZ +
    0.5 * (gl_DepthRange.far + gl_DepthRange.near);
}

// A crossing between the last sample below the isovalue and the point where the ray ends (the
// box exit or the depth buffer's surface), which the sample loop cannot see: tested at that
// end point, which becomes the bracket's upper end.
bool fc_crossingAtEnd()
{
  vec3 bound = mix(in_texMin[0], in_texMax[0], step(0.0, g_dirStep));
  vec3 toBound = mix(vec3(1e30), (bound - fc_belowPos) / g_dirStep, notEqual(g_dirStep, vec3(0.0)));
  float toEnd = min(min(toBound.x, toBound.y), toBound.z);
  toEnd = min(toEnd, dot(g_terminatePos - fc_belowPos, g_dirStep) / dot(g_dirStep, g_dirStep));
  if (!(toEnd > 0.0))
  {
    return false;
  }
  vec3 end = fc_belowPos + min(toEnd, 1.0) * g_dirStep;
  float v = fc_value(end);
  if (v < fc_isoN || !fc_focusHere(end, fc_belowValue <= fc_isoN))
  {
    return false;
  }
  fc_abovePos = end;
  fc_aboveValue = v;
  return true;
}

// The style pass's focus-diffuse pass draws over the depth buffer of the frame's final pass
// (fc_keptDepth 1 or 2). It holds the focus depth wherever the focus lies (the seek through a
// saturated context is then on), pushed behind the hit for the line overlay, and elsewhere the
// depth that was there before the volume (the far plane over the background). The pass keeps
// that depth (focus_depth_exit.glsl) and marches two steps past it. With fc_keptDepth 2 (a ray
// keeps one step along its way: no adaptive sampling) it also saves the march before that depth:
// a ray whose kept depth, less the largest push, lies beyond the box met no focus in the final
// pass, which sought the focus to the box's exit, and ends before its first sample; any other
// ray starts a few steps before the depth, on its own sample lattice (the final pass found no
// crossing before it, so the first crossing after the start is the same one). The guard is the
// push: a hit near the box's back face, pushed behind it, must not end early.

// Whole steps from the ray's first sample to the nearest sample the hit can lie behind, less
// two (called before the ray is lengthened two steps past the depth).
float fc_stepsBeforeKeptDepth()
{
  // the push is at most the bias and the slope term at its steepest (facing 0.05, see
  // focus_exit.glsl), with a pixel no smaller than at the hit (the pushed depth is further)
  vec4 endEye = fc_texToView * vec4(g_terminatePos, 1.0);
  bool perspective = in_projectionMatrix[2][3] != 0.0;
  float pixelMM = 2.0 * (perspective ? -endEye.z / endEye.w : 1.0) * in_inverseWindowSize.y / in_projectionMatrix[1][1];
  float behind = (fc_depthBias + fc_depthSlope * pixelMM * 20.0) / (in_sampleDistance * fc_rayStep);
  return floor(g_terminatePointMax - g_currentT - behind) - 2.0;
}

bool fc_outsideBox(vec3 p)
{
  return any(lessThan(p, in_texMin[0])) || any(greaterThan(p, in_texMax[0]));
}

bool fc_keptDepthMissesFocus(float k)
{
  return fc_keptDepth == 2 && k > 0.0 &&
    fc_outsideBox(g_dataPos + k * g_dirStep);
}

bool fc_nearStart = false;  // the ray started near the kept depth (fc_startNearDepth)

void fc_startNearDepth(float k)
{
  vec3 start = g_dataPos + k * g_dirStep;
  if (fc_keptDepth != 2 || !(k > 0.0) || fc_outsideBox(start))
  {
    return;
  }
  // the sample before the start was below the isovalue in the final pass; if it is not, the
  // depth VTK sampled for this pixel is not the one the final pass wrote: march from the entry
  float below = fc_value(start - g_dirStep);
  if (below >= fc_isoN)
  {
    return;
  }
  fc_nearStart = true;
  g_dataPos = start;
  g_currentT += k;
  fc_belowPos = start - g_dirStep;
  fc_belowValue = below;
}

// A ray started near the depth that met no focus there (the depth VTK samples for this pixel
// differs from the one the final pass wrote, as it can along the silhouette) marches again from
// the box entry to the box exit, whatever that depth.
bool fc_restartFromEntry()
{
  if (!fc_nearStart)
  {
    return false;
  }
  fc_nearStart = false;
  fc_seeking = true;
  g_exit = false;
  g_dataPos = g_rayOrigin;
  g_currentT = 0.0;
  g_terminatePointMax = 1.0e6;
  g_terminatePos = g_dataPos + g_terminatePointMax * g_dirStep;
  fc_belowPos = ip_textureCoords.xyz;
  fc_belowValue = fc_isoN;
  return true;
}
