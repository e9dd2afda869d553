#pragma once
/// \file include_simbody.hpp
/// The one place TaskMatrix includes Simbody. Debian's Simbody libraries are built without
/// NDEBUG, and several Simbody classes change layout with it: a program that sees Simbody's
/// headers with NDEBUG defined disagrees with the library about those layouts and crashes inside
/// it. So NDEBUG is undefined around the include and restored afterwards; the user's own asserts
/// are unaffected. tests/simbody/ndebug_test.cpp proves it in a -DNDEBUG -O2 build.

#pragma push_macro("NDEBUG")
#undef NDEBUG
#include <Simbody.h>
#pragma pop_macro("NDEBUG")
