#!/bin/sh
# Import the GIS example (make_gis_example.py) into basin_gis.aqm and mesh it:
#   sh examples/gis/import.sh [AQMESH] [OUTDIR]
set -e
here=$(cd "$(dirname "$0")" && pwd)
aq=${1:-$here/../../build/aqmesh}
cd "$here"
"$aq" import basin.gpkg --layer zones --material-field mat --name-field name \
  --spacing 200 --spacing-field spacing \
  --rivers basin.gpkg --river-layer rivers --river-name-field name --width-field width \
  --wells basin.gpkg --well-layer wells --well-spacing 40 \
  --boundaries basin.gpkg --boundary-layer heads --head-field head \
  --layers layers.txt -o basin_gis.aqm
"$aq" basin_gis.aqm -o "${2:-$here/out}"
