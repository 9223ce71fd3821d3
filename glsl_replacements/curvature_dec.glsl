// Principal curvatures of the focus surface (thesis §3.2.3.2, Eq 3.5-3.8, after Kindlmann et
// al. 2003), in eye coordinates (1/mm): the Hessian H by central differences of the gradient,
// P = I - n n^T with n = -g/|g| (the outward normal: values fall outwards), the geometry tensor
// G = -P H P / |g|, its trace T and Frobenius norm F, k1,2 = (T +- sqrt(2F^2 - T^2)) / 2 with the
// square root clamped at 0 (rounding can make its argument slightly negative). A point where
// the gradient vanishes has no surface direction: both curvatures are 0 there.
vec2 fc_curvatures(vec3 p)
{
  mat3 toEye = inverse(mat3(fc_texToView));  // eye vectors -> texture vectors
  vec3 h = in_cellStep[0];
  mat3 Ht = mat3(
    (fc_gradient(p + vec3(h.x, 0.0, 0.0)) - fc_gradient(p - vec3(h.x, 0.0, 0.0))) / (2.0 * h.x),
    (fc_gradient(p + vec3(0.0, h.y, 0.0)) - fc_gradient(p - vec3(0.0, h.y, 0.0))) / (2.0 * h.y),
    (fc_gradient(p + vec3(0.0, 0.0, h.z)) - fc_gradient(p - vec3(0.0, 0.0, h.z))) / (2.0 * h.z));
  mat3 H = transpose(toEye) * (0.5 * (Ht + transpose(Ht))) * toEye;
  vec3 g = transpose(toEye) * fc_gradient(p);
  float len = length(g);
  if (!(len > 1e-30) || isinf(len))
  {
    return vec2(0.0);
  }
  vec3 n = -g / len;
  mat3 P = mat3(1.0) - outerProduct(n, n);
  mat3 G = -(P * H * P) / len;
  float T = G[0][0] + G[1][1] + G[2][2];
  float F2 = dot(G[0], G[0]) + dot(G[1], G[1]) + dot(G[2], G[2]);
  float root = sqrt(max(2.0 * F2 - T * T, 0.0));
  return 0.5 * vec2(T + root, T - root);
}

// The curvature layer (fc_layerMode 4) writes 0.5 + 0.5 k / scale into red (k1) and green (k2).
void fc_curvatureLayer(vec2 k, inout vec3 diffuse)
{
  if (fc_layerMode == 4)
  {
    diffuse = vec3(clamp(0.5 + 0.5 * k * fc_curvatureScale, 0.0, 1.0), 0.0);
  }
}
