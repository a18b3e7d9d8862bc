// The C++20 build of hpp_test.cpp: the same checks with the std::span overloads of
// include/lrb.hpp (functions hpptest20_*).
#include "hpp_test.cpp"
