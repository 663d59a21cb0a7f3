/* The trace writer's hot path in C: a chunk stream's messages packed into its buffer, as
 * skinnerlab/trace/layout.py's Python twin (_Stream) packs them, byte for byte.
 *
 * One call a message (Stream.add) notes the message's log time in the chunk's span, its log
 * time and offset in its channel's index, and lays its record out (MCAP spec, "Message": opcode,
 * record length, channel id, sequence, log time, publish time, all little-endian, then the data)
 * into a buffer kept from chunk to chunk, grown to twice its size, at least, when a message does
 * not fit. A value out of its field's range raises struct.error, as the twin's struct call does,
 * before anything changes. Built by setup.py where a C compiler is; the Python twin runs
 * elsewhere, or with SKINNERLAB_PURE_PYTHON=1.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>
#include <string.h>

#define HEAD 31          /* opcode 1, length 8, channel 2, sequence 4, log time 8, publish time 8 */
#define FIELDS (HEAD - 9) /* what the record length counts besides the data */
#define OPCODE_MESSAGE 0x05

static PyObject *struct_error; /* struct.error: what the twin's pack_into raises */

typedef struct {
    PyObject_HEAD
    PyObject *records;              /* the buffer, a bytearray */
    Py_ssize_t size;                /* bytes of this chunk's records */
    unsigned long long start_time;  /* the span of its messages' log times */
    unsigned long long end_time;
    PyObject *indexes;              /* channel id -> [log time, offset, ...] */
    Py_ssize_t limit;               /* add() says a chunk is full past this many bytes */
} Stream;

static int
Stream_init(Stream *self, PyObject *args, PyObject *kwds)
{
    Py_ssize_t first, limit;
    static char *keywords[] = {"first_size", "limit", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "nn", keywords, &first, &limit))
        return -1;
    if (first < 0) {
        PyErr_SetString(PyExc_ValueError, "first_size must not be negative");
        return -1;
    }
    PyObject *records = PyByteArray_FromStringAndSize(NULL, first);
    if (records == NULL)
        return -1;
    memset(PyByteArray_AS_STRING(records), 0, (size_t)first);
    PyObject *indexes = PyDict_New();
    if (indexes == NULL) {
        Py_DECREF(records);
        return -1;
    }
    Py_XSETREF(self->records, records);
    Py_XSETREF(self->indexes, indexes);
    self->size = 0;
    self->start_time = ~0ULL;
    self->end_time = 0;
    self->limit = limit;
    return 0;
}

static int
Stream_traverse(Stream *self, visitproc visit, void *arg)
{
    Py_VISIT(self->records);
    Py_VISIT(self->indexes);
    return 0;
}

static int
Stream_clear(Stream *self)
{
    Py_CLEAR(self->records);
    Py_CLEAR(self->indexes);
    return 0;
}

static void
Stream_dealloc(Stream *self)
{
    PyObject_GC_UnTrack(self);
    Stream_clear(self);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *
Stream_reset(Stream *self, PyObject *Py_UNUSED(ignored))
{
    PyObject *indexes = PyDict_New();
    if (indexes == NULL)
        return NULL;
    Py_XSETREF(self->indexes, indexes);
    self->size = 0;
    self->start_time = ~0ULL;
    self->end_time = 0;
    Py_RETURN_NONE;
}

/* The unsigned value of ``number`` if it fits in ``bits`` bits; else struct.error, as struct says it. */
static int
field(PyObject *number, int bits, unsigned long long *value)
{
    /* an int, or anything with __index__ (a NumPy integer), as struct takes it */
    PyObject *integer = PyNumber_Index(number);
    if (integer == NULL) {
        if (PyErr_ExceptionMatches(PyExc_TypeError)) {
            PyErr_Clear();
            PyErr_SetString(struct_error, "required argument is not an integer");
        }
        return -1;
    }
    unsigned long long v = PyLong_AsUnsignedLongLong(integer);
    Py_DECREF(integer);
    if (v == (unsigned long long)-1 && PyErr_Occurred()) {
        if (!PyErr_ExceptionMatches(PyExc_OverflowError))
            return -1;
        PyErr_Clear();
        PyErr_SetString(struct_error, "argument out of range");
        return -1;
    }
    if (bits < 64 && v >> bits) {
        PyErr_SetString(struct_error, "argument out of range");
        return -1;
    }
    *value = v;
    return 0;
}

static void
little(char *at, unsigned long long value, int bytes)
{
    for (int i = 0; i < bytes; i++) {
        at[i] = (char)(value & 0xff);
        value >>= 8;
    }
}

/* add(channel_id, log_time, data, publish_time, sequence) -> whether the chunk is now full */
static PyObject *
Stream_add(Stream *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "add() takes channel_id, log_time, data, publish_time, sequence");
        return NULL;
    }
    unsigned long long channel, log_time, publish_time, sequence;
    if (field(args[0], 16, &channel) < 0 || field(args[1], 64, &log_time) < 0 ||
        field(args[3], 64, &publish_time) < 0 || field(args[4], 32, &sequence) < 0)
        return NULL;
    PyObject *data = args[2];
    if (!PyBytes_Check(data)) {
        PyErr_SetString(PyExc_TypeError, "a message's data must be bytes");
        return NULL;
    }
    Py_ssize_t length = PyBytes_GET_SIZE(data);
    Py_ssize_t start = self->size;
    if (length > PY_SSIZE_T_MAX - HEAD - start) {
        PyErr_SetString(PyExc_OverflowError, "the chunk would be too large");
        return NULL;
    }
    Py_ssize_t end = start + HEAD + length;

    PyObject *index = PyDict_GetItemWithError(self->indexes, args[0]);
    if (index == NULL) {
        if (PyErr_Occurred())
            return NULL;
        index = PyList_New(0);
        if (index == NULL)
            return NULL;
        int failed = PyDict_SetItem(self->indexes, args[0], index);
        Py_DECREF(index); /* the dict holds it */
        if (failed < 0)
            return NULL;
    }
    PyObject *offset = PyLong_FromSsize_t(start);
    if (offset == NULL)
        return NULL;
    int failed = PyList_Append(index, args[1]) < 0 || PyList_Append(index, offset) < 0;
    Py_DECREF(offset);
    if (failed)
        return NULL;

    Py_ssize_t have = PyByteArray_GET_SIZE(self->records);
    if (end > have) { /* grown to twice its size, at least, as the twin's room() */
        Py_ssize_t grow = end - have > have ? end - have : have;
        if (PyByteArray_Resize(self->records, have + grow) < 0)
            return NULL;
        memset(PyByteArray_AS_STRING(self->records) + have, 0, (size_t)grow);
    }
    if (log_time < self->start_time)
        self->start_time = log_time;
    if (log_time > self->end_time)
        self->end_time = log_time;
    char *at = PyByteArray_AS_STRING(self->records) + start;
    at[0] = OPCODE_MESSAGE;
    little(at + 1, (unsigned long long)(FIELDS + length), 8);
    little(at + 9, channel, 2);
    little(at + 11, sequence, 4);
    little(at + 15, log_time, 8);
    little(at + 23, publish_time, 8);
    memcpy(at + HEAD, PyBytes_AS_STRING(data), (size_t)length);
    self->size = end;
    if (end > self->limit)
        Py_RETURN_TRUE;
    Py_RETURN_FALSE;
}

static PyMethodDef Stream_methods[] = {
    {"add", (PyCFunction)(void (*)(void))Stream_add, METH_FASTCALL,
     "add(channel_id, log_time, data, publish_time, sequence) -> bool: pack one message; whether the chunk is full"},
    {"reset", (PyCFunction)Stream_reset, METH_NOARGS, "Empty, for the next chunk (the buffer is kept)."},
    {NULL, NULL, 0, NULL},
};

static PyMemberDef Stream_members[] = {
    {"records", T_OBJECT, offsetof(Stream, records), READONLY, "the buffer; its first size bytes are the chunk's"},
    {"size", T_PYSSIZET, offsetof(Stream, size), READONLY, "bytes of the chunk's message records"},
    {"start_time", T_ULONGLONG, offsetof(Stream, start_time), READONLY, "the earliest log time (of a chunk with messages)"},
    {"end_time", T_ULONGLONG, offsetof(Stream, end_time), READONLY, "the latest log time"},
    {"indexes", T_OBJECT, offsetof(Stream, indexes), READONLY, "channel id -> [log time, offset, ...]"},
    {"limit", T_PYSSIZET, offsetof(Stream, limit), READONLY, "the chunk is full past this many bytes"},
    {NULL, 0, 0, 0, NULL},
};

static PyTypeObject StreamType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "skinnerlab.trace._stream.Stream",
    .tp_doc = "The messages of one chunk stream in progress, packed into a buffer kept from chunk to chunk.",
    .tp_basicsize = sizeof(Stream),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Stream_init,
    .tp_dealloc = (destructor)Stream_dealloc,
    .tp_traverse = (traverseproc)Stream_traverse,
    .tp_clear = (inquiry)Stream_clear,
    .tp_methods = Stream_methods,
    .tp_members = Stream_members,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_stream", "The trace's chunk streams in C (skinnerlab/trace/layout.py).", -1, NULL,
};

PyMODINIT_FUNC
PyInit__stream(void)
{
    PyObject *structs = PyImport_ImportModule("struct");
    if (structs == NULL)
        return NULL;
    struct_error = PyObject_GetAttrString(structs, "error");
    Py_DECREF(structs);
    if (struct_error == NULL)
        return NULL;
    if (PyType_Ready(&StreamType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&StreamType);
    if (PyModule_AddObject(m, "Stream", (PyObject *)&StreamType) < 0) {
        Py_DECREF(&StreamType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
