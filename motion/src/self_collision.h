#pragma once
#include "fcl_util.h"
