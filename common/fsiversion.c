#include "fsiparticipant.h"
const char *const FsiRoleNames[] = {"coupler", "fluid", "solid", "meshmotion"};
