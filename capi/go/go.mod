module ld.local/capi/go

go 1.21
