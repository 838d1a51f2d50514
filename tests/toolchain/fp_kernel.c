/* Built twice: once with the Geode flags (must run under the emulator) and once with
   -msse2 -mfpmath=sse (must die with SIGILL under it), proving that the emulator's CPU model traps SSE. */
#include <stdio.h>

int main(void) {
  volatile double a = 1.5, b = 2.25;
  double s = 0.0;
  for (int i = 0; i < 1000; ++i) s += a * b + (double)i / b;
  printf("%.3f\n", s);
  return s > 0.0 ? 0 : 1;
}
