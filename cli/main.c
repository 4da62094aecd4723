/* main.c -- the aqmesh program (being written). */
#include <stdio.h>
#include "aq_status.h"
int main(void) { printf("%s\n", aq_strerror(AQ_OK)); return 0; }
