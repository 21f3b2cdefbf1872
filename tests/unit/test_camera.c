#include "test_util.h"
int main(void) { const struct CMUnitTest tests[] = {}; return 0; }
