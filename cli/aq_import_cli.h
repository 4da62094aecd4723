/* aq_import_cli.h -- the `aqmesh import` subcommand: its options, its
 * messages and exit status (the library, io/aq_import.h, prints nothing). */
#ifndef AQ_IMPORT_CLI_H
#define AQ_IMPORT_CLI_H

/* Run `aqmesh import ARGS` (argv[0] is "import").  Returns the exit status:
 * 0 done, 1 the import failed, 2 a bad command line. */
int aq_import_main(int argc, char **argv);

#endif /* AQ_IMPORT_CLI_H */
