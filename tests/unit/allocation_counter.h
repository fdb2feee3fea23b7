#pragma once
// Counts heap allocations (global operator new) so that a test can check that
// a call allocates nothing. Linked into the test binary that includes it.

namespace penmime::test {

long allocations();

}  // namespace penmime::test
