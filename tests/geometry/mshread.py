"""A small reader of Gmsh ASCII meshes (MSH 4.1 and 2.2), Python standard library only, for the
geometry tests: nodes, physical groups and the linear elements of each group.

    m = read("fluid.msh")
    m.nodes            {tag: (x, y, z)}
    m.groups           {name: (dim, [(etype, (node tags...)), ...])}
    m.group_nodes(n)   set of node tags of the elements of group n
    m.version          "4.1" or "2.2"

Element types kept: 2 (triangle), 3 (quadrangle), 4 (tetrahedron), 5 (hexahedron), 6 (prism),
15 (point), 1 (line); others make read() fail, since the solvers read linear elements only."""

NODES_PER_TYPE = {15: 1, 1: 2, 2: 3, 3: 4, 4: 4, 5: 8, 6: 6}
DIM_OF_TYPE = {15: 0, 1: 1, 2: 2, 3: 2, 4: 3, 5: 3, 6: 3}


class Mesh:
    def __init__(self):
        self.version = None
        self.nodes = {}
        self.names = {}       # (dim, physical tag) -> name
        self.elements = []    # (etype, nodes, [physical tags])
        self.groups = {}

    def group_nodes(self, name):
        return {t for _, conn in self.groups[name][1] for t in conn}

    def _build_groups(self):
        for (dim, tag), name in self.names.items():
            self.groups[name] = (dim, [])
        for etype, conn, phys in self.elements:
            for p in phys:
                key = (DIM_OF_TYPE[etype], p)
                if key in self.names:
                    self.groups[self.names[key]][1].append((etype, conn))


class MshError(Exception):
    pass


def _sections(path):
    """{section name: [lines]} of an ASCII .msh file."""
    out, cur, lines = {}, None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("$End"):
                out[cur] = lines
                cur, lines = None, []
            elif line.startswith("$"):
                cur, lines = line[1:], []
            elif cur is not None:
                lines.append(line)
    return out


def read(path):
    sec = _sections(path)
    if "MeshFormat" not in sec:
        raise MshError(path + ": no $MeshFormat")
    version, filetype = sec["MeshFormat"][0].split()[:2]
    if filetype != "0":
        raise MshError(path + ": binary .msh not supported")
    m = Mesh()
    m.version = version
    for line in sec.get("PhysicalNames", [])[1:]:
        dim, tag, name = line.split(None, 2)
        m.names[(int(dim), int(tag))] = name.strip('"')
    if version.startswith("4"):
        _read4(m, sec, path)
    elif version.startswith("2"):
        _read2(m, sec, path)
    else:
        raise MshError(path + ": MSH version " + version + " not supported")
    m._build_groups()
    return m


def _read4(m, sec, path):
    ent = sec["Entities"]
    counts = [int(x) for x in ent[0].split()]
    phys_of = {}  # (dim, entity tag) -> [physical tags]
    row = 1
    for dim in range(4):
        for _ in range(counts[dim]):
            v = ent[row].split()
            row += 1
            tag = int(v[0])
            k = 4 if dim == 0 else 7
            nphys = int(v[k])
            phys_of[(dim, tag)] = [abs(int(p)) for p in v[k + 1:k + 1 + nphys]]
    lines = sec["Nodes"]
    nblocks = int(lines[0].split()[0])
    row = 1
    for _ in range(nblocks):
        _, _, param, n = (int(x) for x in lines[row].split())
        if param:
            raise MshError(path + ": parametric nodes not supported")
        tags = [int(t) for t in lines[row + 1:row + 1 + n]]
        for i, t in enumerate(tags):
            x, y, z = (float(c) for c in lines[row + 1 + n + i].split()[:3])
            m.nodes[t] = (x, y, z)
        row += 1 + 2 * n
    lines = sec["Elements"]
    nblocks = int(lines[0].split()[0])
    row = 1
    for _ in range(nblocks):
        dim, etag, etype, n = (int(x) for x in lines[row].split())
        if etype not in NODES_PER_TYPE:
            raise MshError("%s: element type %d not supported" % (path, etype))
        phys = phys_of.get((dim, etag), [])
        k = NODES_PER_TYPE[etype]
        for line in lines[row + 1:row + 1 + n]:
            v = [int(x) for x in line.split()]
            m.elements.append((etype, tuple(v[1:1 + k]), phys))
        row += 1 + n


def _read2(m, sec, path):
    for line in sec["Nodes"][1:]:
        v = line.split()
        m.nodes[int(v[0])] = (float(v[1]), float(v[2]), float(v[3]))
    for line in sec["Elements"][1:]:
        v = [int(x) for x in line.split()]
        etype, ntags = v[1], v[2]
        if etype not in NODES_PER_TYPE:
            raise MshError("%s: element type %d not supported" % (path, etype))
        phys = [v[3]] if ntags > 0 else []
        m.elements.append((etype, tuple(v[3 + ntags:3 + ntags + NODES_PER_TYPE[etype]]), phys))
