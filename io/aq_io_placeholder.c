typedef int aq_io_placeholder_t;
