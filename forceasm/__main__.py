from forceasm.cli import main

raise SystemExit(main())
