/* placeholder so the layers library has a source until layers/ lands */
typedef int aq_layers_placeholder_t;
