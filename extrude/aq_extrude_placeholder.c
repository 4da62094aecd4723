typedef int aq_extrude_placeholder_t;
