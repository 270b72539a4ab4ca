from dedp_sumo.cli import main

raise SystemExit(main())
