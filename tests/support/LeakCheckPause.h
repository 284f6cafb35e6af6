// Pauses LeakSanitizer around third-party code that leaks (a no-op without AddressSanitizer).
#ifndef NEEDLEPLAN_TESTS_LEAK_CHECK_PAUSE_H
#define NEEDLEPLAN_TESTS_LEAK_CHECK_PAUSE_H

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace testing_support
{
    /** While it lives, allocations are not recorded as leaks. Use it only around OMPL calls
        known to leak, and say which. */
    struct LeakCheckPause
    {
#if defined(__SANITIZE_ADDRESS__)
        LeakCheckPause()
        {
            __lsan_disable();
        }
        ~LeakCheckPause()
        {
            __lsan_enable();
        }
        LeakCheckPause(const LeakCheckPause &) = delete;
        LeakCheckPause &operator=(const LeakCheckPause &) = delete;
#endif
    };
}  // namespace testing_support

#endif
