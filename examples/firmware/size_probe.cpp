// Out-of-line instantiations for the size report: nm -S gives the code bytes of update() and check(),
// -fstack-usage their stack, and the size of the two probe objects is sizeof(detector).
#include <bdd/detector.hpp>

template class bdd::detector<11, 3, bdd::q16_16>;
template class bdd::detector<11, 3, float>;

bdd::detector<11, 3, bdd::q16_16> bdd_probe_detector_q16;
bdd::detector<11, 3, float> bdd_probe_detector_f32;
