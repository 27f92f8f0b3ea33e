// A bench file that reaches for the records: the bench knows no record, so this must not compile.
#include "ldvrig/rig/records/result_store.hpp"
