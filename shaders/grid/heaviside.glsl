// Smeared Heaviside of level_set.cpp (Sussman, Smereka & Osher 1994) as the CPU rounds
// it, and the double sine/cosine it needs: GLSL has no double sin/cos and its float ones
// are not correctly rounded, so both come from a double series here (the sine rounded to
// float matches the CPU's sinf to its rounding, the cosine is the CPU's double cos to
// ~1e-16). Include after enabling GL_ARB_gpu_shader_fp64.
const float kPi = 3.14159265358979323846;
/// sin(x) in double for |x| <= pi: x * (1 - x^2/3! + x^4/5! - ...) to x^25 (the first
/// dropped term is below 1e-17 for |x| <= pi/2; callers halve larger angles).
double sin_series(double x) {
  const double x2 = x * x;
  double term = x, sum = x;
  for (int k = 1; k <= 12; ++k) {
    term *= -x2 / double((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
/// sin(x), |x| <= pi, via sin x = 2 sin(x/2) cos(x/2), cos(x/2) = 1 - 2 sin^2(x/4).
double sin_d(double x) {
  const double s2 = sin_series(0.5 * x), s4 = sin_series(0.25 * x);
  return 2.0 * s2 * (1.0 - 2.0 * s4 * s4);
}
/// cos(x), |x| <= pi: 1 - 2 sin^2(x/2).
double cos_d(double x) {
  const double s = sin_series(0.5 * x);
  return 1.0 - 2.0 * s * s;
}
/// smeared_heaviside (level_set.cpp): float arithmetic, the sine as sinf would give it.
float heaviside(float x, float eps) {
  if (x < -eps) return 0.0;
  if (x > eps) return 1.0;
  precise const float t = x / eps;
  precise const float arg = kPi * t;
  const float sn = float(sin_d(double(arg)));
  precise const float h = 0.5 * (1.0 + t + sn / kPi);
  return h;
}
