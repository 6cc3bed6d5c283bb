// A shared library named like a plugin that exports no entry point (e.g. forgot the macro).
#include <boost/config.hpp>

extern "C" BOOST_SYMBOL_EXPORT int reconplan_not_the_entry_point() { return 1; }
