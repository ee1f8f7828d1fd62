// Double-precision helpers of the per-bubble kernels (needs GL_ARB_gpu_shader_fp64;
// include after sph_bubble_common.glsl).
#ifndef BUBBLES_SHADERS_SPH_BUBBLE_FP64_GLSL
#define BUBBLES_SHADERS_SPH_BUBBLE_FP64_GLSL
double unpack_double(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }

/// pow_0687 (bubble_forces.cpp): x^0.687 from tables and a binomial series; outside
/// [2^-64, 2^64) (never reached by a bubble's Reynolds number) float pow.
double pow_0687(double x) {
  const double kC16[16] = double[16](1.0LF, 1.0425286071106916LF, 1.0842808384196432LF, 1.1253128957134617LF,
                                     1.1656741856369319LF, 1.205408438396623LF, 1.2445545979762738LF,
                                     1.2831475387678677LF, 1.3212186485205633LF, 1.3587963070603246LF,
                                     1.3959062828280611LF, 1.432572063953544LF, 1.4688151366899751LF,
                                     1.5046552211543558LF, 1.5401104721625354LF, 1.5751976513152075LF);
  const double kInv16[16] = double[16](1.0LF, 0.94117647058823528LF, 0.88888888888888884LF, 0.84210526315789469LF,
                                       0.80000000000000004LF, 0.76190476190476186LF, 0.72727272727272729LF,
                                       0.69565217391304346LF, 0.66666666666666663LF, 0.64000000000000001LF,
                                       0.61538461538461542LF, 0.59259259259259256LF, 0.5714285714285714LF,
                                       0.55172413793103448LF, 0.53333333333333333LF, 0.5161290322580645LF);
  const double kLo8[8] = double[8](1.0LF, 1.6099322752422436LF, 2.5918819308666672LF, 4.1727543741194326LF,
                                   6.7178519435531223LF, 10.815286664225006LF, 17.411879066732858LF,
                                   28.031946082148025LF);
  const double kHi8[16] = double[16](5.8118333220700284e-14LF, 2.6228533378529842e-12LF, 1.1836815081675959e-10LF,
                                     5.3418995738619093e-09LF, 2.4107744237215618e-07LF, 1.0879712809479834e-05LF,
                                     0.00049099637714768954LF, 0.022158438057491542LF, 1.0LF, 45.129534735500464LF,
                                     2036.674905442743LF, 91914.190890100406LF, 4148044.6704602065LF,
                                     187199326.03994146LF, 8448218486.9818153LF, 381264169661.34302LF);
  const double kB[9] = double[9](0.68700000000000006LF, -0.1075155LF, 0.047055950499999999LF, -0.027210103376625001LF,
                                 0.018029414497351726LF, -0.012960144121179665LF, 0.0098367493879753659LF,
                                 -0.0077624248607860609LF, 0.0063074014452142732LF);
  const uvec2 bits = unpackDouble2x32(x);
  const int e = int((bits.y >> 20) & 0x7ffu) - 1023;
  if ((bits.y >> 31) != 0u || e < -64 || e > 63) return double(pow(float(x), 0.687));
  const int j = int((bits.y >> 16) & 0xfu);
  const double m = packDouble2x32(uvec2(bits.x, (bits.y & 0x000fffffu) | 0x3ff00000u));
  precise double t = (m - (1.0LF + double(j) * 0.0625LF)) * kInv16[j];
  precise double s = kB[8];
  for (int q = 7; q >= 0; --q) s = kB[q] + t * s;
  const int eb = e + 64;
  precise double r = (1.0LF + t * s) * kC16[j] * kLo8[eb & 7] * kHi8[eb >> 3];
  return r;
}

#endif
