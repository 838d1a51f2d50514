#include "naokit/version.h"

#define NAOKIT_STR2(x) #x
#define NAOKIT_STR(x) NAOKIT_STR2(x)

namespace naokit {

const char* versionString() { return NAOKIT_VERSION; }

const char* buildDescription() {
  return "gcc " __VERSION__
#if defined(__x86_64__)
         ", x86-64"
#elif defined(__i386__)
         ", i386"
#endif
#if defined(__SSE__)
         ", SSE"
#else
         ", no SSE"
#endif
#if defined(__3dNOW__)
         ", 3DNow!"
#endif
#if defined(__MMX__)
         ", MMX"
#endif
#if defined(__SSE_MATH__)
         ", SSE maths"
#else
         ", x87 maths"
#endif
#if defined(__SANITIZE_ADDRESS__)
         ", AddressSanitizer"
#endif
      ;
}

}  // namespace naokit
