// The bounded JSON reader now lives in the public header (the exhibit's config reads with it too).
#pragma once

#include "vvrt/raycast/json_input.h"
