// AddressSanitizer's defaults for the harnesses (the environment's ASAN_OPTIONS still apply over
// them). LeakSanitizer's suppressions (tests/sanitizers/lsan.supp) name VTK functions, and VTK is
// built without frame pointers: the fast unwinder stops short of those frames, so allocation
// stacks are taken with the slow one, in a campaign as in a sanitizer build's corpus replay. An
// allocation beyond what can be had fails as it does without the sanitizer (std::bad_alloc, which
// read_mesh turns into an InputError), rather than aborting the process.
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0:allocator_may_return_null=1"; }
