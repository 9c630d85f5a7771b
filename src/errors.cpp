// errors.h is header-only; this unit keeps one definition of the vtables in the library.
#include "facade/errors.h"
