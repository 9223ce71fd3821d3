// Hit refinement by regula falsi with the Illinois modification: the next point is where the
// straight line through the bracket ends' values crosses the isovalue, so a smooth field needs a
// few fetches where bisection needs ten. Parametrised by t in [0, 1] from below to above.
// Safety: the bracket [ta, tb] always holds a sign change and every point lies inside it; when
// two steps did not halve it (non-monotone or strongly curved data) the next fetch is at the
// midpoint, so the bracket at least halves every three fetches; a ratio that is not in [0, 1]
// (NaN) also falls back to the midpoint. The hit is the false-position point of the final
// bracket. It stops after fc_refineSteps fetches, or when the bracket or the distance from the
// last fetch to the new estimate is within fc_refineTolerance voxels.

// The false-position point of the bracket (fa < 0 <= fb), the midpoint if that is undefined.
float fc_falsePosition(float ta, float fa, float tb, float fb)
{
  float r = fa / (fa - fb);
  return (r >= 0.0 && r <= 1.0) ? mix(ta, tb, r) : 0.5 * (ta + tb);
}

vec3 fc_refine(vec3 below, vec3 above)
{
  if (fc_refineSteps <= 0)
  {
    return above;
  }
  // the bracket ends' values: fa < 0 <= fb (a ray entering at or above the isovalue is a cap,
  // not refined)
  float fa = fc_belowValue - fc_isoN;
  float fb = fc_aboveValue - fc_isoN;
  float lengthVox = length((above - below) / in_cellStep[0]);
  float ta = 0.0;
  float tb = 1.0;
  float guess = fc_falsePosition(ta, fa, tb, fb);  // the best estimate of the crossing
  float t = guess;                                  // the next point to fetch
  float checkedWidth = 1.0;
  int moved = 0;  // the end that moved last: -1 below, +1 above
  for (int i = 0; i < fc_refineSteps; ++i)
  {
    float f = fc_value(mix(below, above, t)) - fc_isoN;
    if (f < 0.0)
    {
      ta = t;
      fa = f;
      fb *= moved < 0 ? 0.5 : 1.0;  // Illinois: the same end twice halves the other's value
      moved = -1;
    }
    else
    {
      tb = t;
      fb = f;
      fa *= moved > 0 ? 0.5 : 1.0;
      moved = 1;
    }
    guess = fc_falsePosition(ta, fa, tb, fb);
    if (min(tb - ta, abs(guess - t)) * lengthVox <= fc_refineTolerance)
    {
      break;
    }
    t = guess;
    if ((i & 1) == 1)
    {
      t = tb - ta > 0.5 * checkedWidth ? 0.5 * (ta + tb) : guess;  // stalled: bisect
      checkedWidth = tb - ta;
    }
  }
  return mix(below, above, guess);
}
